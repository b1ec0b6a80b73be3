#include "client/spec_command.h"

#include <iostream>
#include <memory>
#include <string>

#include "client/exit_codes.h"
#include "sim/spec/defaults.h"
#include "sim/spec/json.h"
#include "client/spec_loading.h"

namespace uavrecon::client {
namespace {
namespace v1 = ::uavrecon::v1;

int PrintSpec(const v1::MissionSpec& spec) {
  absl::StatusOr<std::string> json = spec::MissionSpecToJson(spec);
  if (!json.ok()) {
    std::cerr << json.status().message() << "\n";
    return kExitError;
  }
  std::cout << *json;
  return kExitOk;
}

int PrintDefault() { return PrintSpec(spec::DefaultMissionSpec()); }

int Validate(const std::string& path) {
  auto spec = LoadAndValidateSpec(path);
  if (!spec.ok()) {
    std::cerr << spec.status().message() << "\n";
    return kExitBadInput;
  }
  // Issue 18: advice for objects the defaults were not made for (exit 0: the spec is valid).
  PrintSpecWarnings(*spec, path, std::cerr);
  return PrintSpec(*spec);
}

}  // namespace

void AddSpecCommand(CLI::App& app, int* exit_code) {
  CLI::App* spec = app.add_subcommand("spec", "Print or validate mission specs (JSON)");
  spec->require_subcommand(1);

  CLI::App* print_default = spec->add_subcommand("default", "Print the default spec as JSON");
  print_default->callback([exit_code] { *exit_code = PrintDefault(); });

  CLI::App* validate = spec->add_subcommand(
      "validate", "Validate a spec file and print it filled with defaults (exit 2 on problems)");
  auto path = std::make_shared<std::string>();
  validate->add_option("file", *path, "Spec file, or - for standard input")->required();
  validate->callback([exit_code, path] { *exit_code = Validate(*path); });
}

}  // namespace uavrecon::client
