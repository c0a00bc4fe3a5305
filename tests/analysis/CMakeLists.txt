aeoss_test(analysis_test SOURCES truth_test.cpp truth_image_test.cpp acquire_test.cpp
           LIBS aeoss_app aeoss_analysis OpenEXR::OpenEXR)
