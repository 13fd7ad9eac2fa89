# fzm_contract: the system's contract as plain data (no DDS) — the topic
# catalogue (names, IDL types, keys, QoS specs, rates, publishers and
# subscribers) and the docs/topics.md table made from it. fzm_dds binds it to
# the generated types; DDS-free code (figures, plots, orchestration) uses it alone.
fzm_library(fzm_contract INSTALL SOURCES src/qos.cpp src/catalogue.cpp)
