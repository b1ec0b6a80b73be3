#include "sim/spec/json.h"

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <set>
#include <sstream>
#include <vector>

#include "absl/status/status.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/util/json_util.h"
#include "nlohmann/json.hpp"
#include "proto/json.h"
#include "sim/spec/defaults.h"

namespace uavrecon::spec {
namespace {

using google::protobuf::Descriptor;
using google::protobuf::FieldDescriptor;
using uavrecon::v1::MissionSpec;

std::string JoinPath(const std::string& parent, const std::string& field) {
  return parent.empty() ? field : absl::StrCat(parent, ".", field);
}

const FieldDescriptor* FindField(const Descriptor* descriptor, const std::string& key) {
  if (const FieldDescriptor* field = descriptor->FindFieldByName(key)) return field;
  for (int i = 0; i < descriptor->field_count(); ++i) {
    if (descriptor->field(i)->json_name() == key) return descriptor->field(i);
  }
  return nullptr;
}

const char* JsonTypeName(const nlohmann::json& value) { return value.type_name(); }

// Overlays `user` onto `merged` (the defaults, printed with proto field names), guided by the
// message descriptor so nested messages merge field by field while scalars, enums and
// repeated fields are replaced. Collects every unknown field or misplaced object.
void MergeOnto(const Descriptor* descriptor, const nlohmann::json& user, nlohmann::json& merged,
               const std::string& path, std::vector<std::string>* problems) {
  for (const auto& [key, value] : user.items()) {
    const std::string field_path = JoinPath(path, key);
    const FieldDescriptor* field = FindField(descriptor, key);
    if (field == nullptr) {
      problems->push_back(
          absl::StrCat(field_path, " is not a field of ", descriptor->full_name()));
      continue;
    }
    if (value.is_null()) continue;  // null keeps the default, as an absent field does.
    const std::string& name = field->name();
    const bool is_submessage =
        field->type() == FieldDescriptor::TYPE_MESSAGE && !field->is_repeated();
    if (is_submessage) {
      if (!value.is_object()) {
        problems->push_back(absl::StrCat(JoinPath(path, name), " must be a JSON object, got ",
                                         JsonTypeName(value)));
        continue;
      }
      nlohmann::json& target = merged[name];
      if (!target.is_object()) target = nlohmann::json::object();
      MergeOnto(field->message_type(), value, target, JoinPath(path, name), problems);
      continue;
    }
    merged[name] = value;
  }
}

// Parses `text` with nlohmann's parser and refuses a key given twice in one object (the
// parser would keep the last one silently, so a spec could say two things). Throws what
// nlohmann::json::parse throws.
nlohmann::json ParseWithoutDuplicateKeys(std::string_view text, std::string* duplicate_key) {
  using Event = nlohmann::json::parse_event_t;
  // One entry per open object (its keys so far) or array (nullopt).
  std::vector<std::optional<std::set<std::string>>> open;
  auto on_event = [&](int, Event event, nlohmann::json& parsed) {
    switch (event) {
      case Event::object_start: open.emplace_back(std::set<std::string>()); break;
      case Event::array_start: open.emplace_back(std::nullopt); break;
      case Event::object_end:
      case Event::array_end:
        if (!open.empty()) open.pop_back();
        break;
      case Event::key:
        if (!open.empty() && open.back().has_value() && !open.back()->insert(parsed.get<std::string>()).second &&
            duplicate_key->empty()) {
          *duplicate_key = parsed.get<std::string>();
        }
        break;
      case Event::value: break;
    }
    return true;
  };
  return nlohmann::json::parse(text, on_event);
}

nlohmann::json DefaultsAsJson() {
  absl::StatusOr<std::string> text = proto::MessageToJson(DefaultMissionSpec(), proto::JsonStyle::kDocument);
  if (!text.ok()) {  // the defaults are the program's own: a bug, not an input error
    std::cerr << "uavrecon: the default spec does not print: " << text.status() << "\n";
    std::abort();
  }
  return nlohmann::json::parse(*text);
}

}  // namespace

absl::StatusOr<MissionSpec> MissionSpecFromJson(std::string_view json_text) {
  if (json_text.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    return absl::InvalidArgumentError("spec is empty: expected a JSON object");
  }
  const absl::string_view text(json_text.data(), json_text.size());
  if (absl::Status depth = proto::CheckJsonDepth(text, "spec"); !depth.ok()) return depth;
  nlohmann::json user;
  std::string duplicate_key;
  try {
    user = ParseWithoutDuplicateKeys(json_text, &duplicate_key);
  } catch (const nlohmann::json::parse_error& error) {
    return absl::InvalidArgumentError(
        absl::StrCat("spec is not valid JSON at byte ", error.byte, ": ", error.what()));
  } catch (const nlohmann::json::exception& error) {
    // For example a number too large for a double (1e400).
    return absl::InvalidArgumentError(absl::StrCat("spec holds an unreadable value: ", error.what()));
  }
  if (!duplicate_key.empty()) {
    return absl::InvalidArgumentError(
        absl::StrCat("spec has the key '", duplicate_key.substr(0, 80), "' twice in one object; give each field once"));
  }
  if (!user.is_object()) {
    return absl::InvalidArgumentError(
        absl::StrCat("spec must be a JSON object, got ", JsonTypeName(user)));
  }

  static const nlohmann::json* const kDefaults = new nlohmann::json(DefaultsAsJson());
  nlohmann::json merged = *kDefaults;
  std::vector<std::string> problems;
  MergeOnto(MissionSpec::descriptor(), user, merged, "", &problems);
  if (!problems.empty()) {
    return absl::InvalidArgumentError(absl::StrJoin(problems, "\n"));
  }

  MissionSpec spec;
  google::protobuf::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const auto status = google::protobuf::util::JsonStringToMessage(merged.dump(), &spec, options);
  if (!status.ok()) {
    return absl::InvalidArgumentError(
        absl::StrCat("spec has a value of the wrong type: ", status.message().as_string()));
  }
  return spec;
}

absl::StatusOr<MissionSpec> LoadMissionSpecFile(const std::string& path) {
  std::string text;
  if (path == "-") {
    text.assign(std::istreambuf_iterator<char>(std::cin), std::istreambuf_iterator<char>());
  } else {
    std::ifstream file(path, std::ios::binary);
    if (!file) return absl::NotFoundError(absl::StrCat("cannot open spec file ", path));
    std::ostringstream buffer;
    buffer << file.rdbuf();
    text = buffer.str();
  }
  auto spec = MissionSpecFromJson(text);
  if (!spec.ok()) {
    return absl::Status(spec.status().code(),
                        absl::StrCat(path == "-" ? "<stdin>" : path, ": ", spec.status().message()));
  }
  return spec;
}

absl::StatusOr<std::string> MissionSpecToJson(const MissionSpec& spec) {
  return proto::MessageToJson(spec, proto::JsonStyle::kDocument);
}

}  // namespace uavrecon::spec
