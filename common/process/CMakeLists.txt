fzm_library(fzm_process INSTALL
  SOURCES src/child.cpp src/line_splitter.cpp src/binaries.cpp
  PUBLIC_LIBS Threads::Threads)
