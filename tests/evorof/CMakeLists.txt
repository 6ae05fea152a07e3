project_test(evorof_common_test SOURCES common/rng_test.cc common/error_test.cc common/log_test.cc common/config_section_test.cc
             LIBS evorof::evorof)
