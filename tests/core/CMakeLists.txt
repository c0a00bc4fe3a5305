aeoss_test(core_test SOURCES toml_reader_test.cpp random_test.cpp environment_test.cpp LIBS aeoss_core)
