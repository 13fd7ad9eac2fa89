# common/config: the one error type, the YAML primitives, ParamTable.
fzm_gtest(config_test SOURCES config_test.cpp LIBS fzm_config LABELS unit)
