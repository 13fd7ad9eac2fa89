// fzm-logger: records every project topic (serialized CDR) into SQLite.
#include "fzm/logger/service.hpp"

int main(int argc, char** argv) {
  fzm::logger::LoggerService service;
  return fzm::app::run_service(argc, argv, {"fzm-logger", "Records every fzm topic into an SQLite database"},
                               service);
}
