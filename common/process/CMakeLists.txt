fzm_library(fzm_process INSTALL
  SOURCES src/child.cpp src/line_splitter.cpp
  PUBLIC_LIBS Threads::Threads)
