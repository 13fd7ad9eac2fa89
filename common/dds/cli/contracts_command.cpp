#include "contracts_command.hpp"

#include <iostream>

#include "fzm/dds/catalogue.hpp"

namespace fzm::dds {

void add_contracts_commands(CLI::App& root, app::CliContext& context) {
  auto* cmd = root.add_subcommand("contracts", "List the system's topics: name, IDL type, QoS, rate, publishers, subscribers");
  auto markdown = std::make_shared<bool>(false);
  cmd->add_flag("--markdown", *markdown, "print the table of docs/topics.md");
  cmd->callback([&context, markdown] {
    if (*markdown) {
      std::cout << topics_markdown();
    } else {
      for (const auto& s : all_topic_specs()) {
        std::cout << s.name << "  " << s.type_name << (s.keyed ? " (keyed)" : "") << "\n    qos: "
                  << s.qos.describe() << "\n    rate: " << s.rate << "\n    publishers: " << s.publishers
                  << "\n    subscribers: " << s.subscribers << "\n";
      }
    }
    context.exit_code = 0;
  });
}

}  // namespace fzm::dds
