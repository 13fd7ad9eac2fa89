# fzm_security: DDS Security made usable (docs/deploy.md, "DDS Security"):
# the per-role allow-list derived from the topic catalogue, the governance
# and permissions documents, and `fzm security init|add|check`, every
# cryptographic step done by the openssl command-line tool. No DDS: the
# documents are what Fast DDS's builtin plugins read, this library only
# writes and checks them.
fzm_library(fzm_security INSTALL
  SOURCES src/roles.cpp src/openssl.cpp src/documents.cpp src/store.cpp
  PUBLIC_LIBS fzm_contract
  PRIVATE_LIBS fzm_process)

# fzm_security_cli: `fzm security ...`, linked into services/cli.
fzm_library(fzm_security_cli SOURCES cli/src/commands.cpp INCLUDE_DIRS cli/include
  PUBLIC_LIBS fzm_cli_api PRIVATE_LIBS fzm_security)
