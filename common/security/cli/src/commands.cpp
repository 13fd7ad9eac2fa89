#include <iostream>
#include <memory>

#include "fzm/security/cli.hpp"
#include "fzm/security/store.hpp"

namespace fzm::security {
namespace {

struct Options {
  std::string dir;
  std::string name;
  std::string role;
  int days = 365;
};

std::string role_list() {
  std::string s;
  for (const auto& r : roles())
    s += "\n  " + std::string(r.name) + " (identity " + std::string(r.identity) + "): " + std::string(r.what);
  return s;
}

}  // namespace

void add_security_commands(CLI::App& root, app::CliContext& context) {
  auto* security = root.add_subcommand(
      "security",
      "DDS Security: a CA, identities, governance and least-privilege permissions (docs/deploy.md)");
  security->require_subcommand(1);
  auto options = std::make_shared<Options>();

  auto* init = security->add_subcommand(
      "init",
      "create with openssl in DIR a CA (identity and permissions CA), the signed governance and one identity "
      "(key, certificate, signed permissions) per role:" +
          role_list());
  init->add_option("DIR", options->dir, "directory to create (must not hold a CA yet)")->required();
  init->add_option("--days", options->days, "validity of the CA, certificates and permissions")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  init->callback([options, &context] {
    context.exit_code = security::init(options->dir, options->days, std::cout, std::cerr);
  });

  auto* add = security->add_subcommand(
      "add", "add an identity (e.g. a replacement component) signed by DIR's CA, with a role's permissions");
  add->add_option("DIR", options->dir, "a directory made by `fzm security init`")->required();
  add->add_option("NAME", options->name, "the identity: certificate CN and FZM_IDENTITY of the process")
      ->required();
  add->add_option("--role", options->role, "the permissions it gets:" + role_list())->required();
  add->add_option("--days", options->days, "validity of the certificate and permissions")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  add->callback([options, &context] {
    context.exit_code =
        security::add(options->dir, options->name, options->role, options->days, std::cout, std::cerr);
  });

  auto* check = security->add_subcommand(
      "check",
      "verify with openssl that every certificate chains to the CA and is in date, that the governance and "
      "every "
      "permissions document carry the CA's valid signature, and that each grants exactly its role's topics; "
      "prints FILE: problem for each and exits 1 when there is any");
  check->add_option("DIR", options->dir, "a directory made by `fzm security init`")->required();
  check->callback(
      [options, &context] { context.exit_code = security::check(options->dir, std::cout, std::cerr); });
}

}  // namespace fzm::security
