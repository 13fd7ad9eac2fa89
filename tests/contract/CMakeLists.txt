# The contract as plain data: linked without Fast DDS or the generated types
# (tests/dds checks the same catalogue against the generated type support).
fzm_gtest(contract_test SOURCES contract_test.cpp LIBS fzm_contract LABELS unit)
