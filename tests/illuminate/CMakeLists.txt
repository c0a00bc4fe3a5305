aeoss_test(illuminate_test SOURCES illuminate_test.cpp LIBS aeoss_illuminate)
