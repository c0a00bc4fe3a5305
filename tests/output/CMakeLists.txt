aeoss_test(output_test SOURCES output_test.cpp LIBS aeoss_output OpenImageIO::OpenImageIO)
