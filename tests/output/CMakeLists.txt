aeoss_test(output_test SOURCES output_test.cpp disk_full_test.cpp spool_test.cpp zlib_stream_test.cpp
           LIBS aeoss_output OpenImageIO::OpenImageIO ZLIB::ZLIB)
