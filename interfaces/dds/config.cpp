#include "interfaces/dds/config.hpp"

#include <string>

namespace pinblast::dds {

namespace {

bool valid_partition_char(char c) {
  // DDS partition names are matched as fnmatch patterns: '*', '?', '[' and '\' would make one
  // plant's partition match another's.
  return c > ' ' && c < 127 && c != '*' && c != '?' && c != '[' && c != ']' && c != '\\';
}

}  // namespace

std::vector<ConfigProblem> validate(const DdsConfig& config) {
  std::vector<ConfigProblem> problems;
  if (config.domain_id < 0 || config.domain_id > 230) {
    problems.push_back(
        {"domain_id", std::to_string(config.domain_id) + " is outside the allowed range [0, 230]"});
  }
  if (config.partition.empty()) {
    problems.push_back({"partition", "must not be empty"});
  } else {
    for (const char c : config.partition) {
      if (!valid_partition_char(c)) {
        problems.push_back({"partition", "'" + config.partition +
                                             "' has a character outside printable ASCII or one "
                                             "of * ? [ ] \\ (partition names are patterns)"});
        break;
      }
    }
  }
  const auto positive = [&](const char* key, std::int64_t value) {
    if (value <= 0) {
      problems.push_back({key, std::to_string(value) + " ns must be positive"});
    }
  };
  positive("command_deadline_ns", config.command_deadline_ns);
  positive("command_lifespan_ns", config.command_lifespan_ns);
  positive("controller_lease_ns", config.controller_lease_ns);
  return problems;
}

std::string domain_xml(const DdsConfig& config) {
  std::string xml = config.loopback ? loopback_xml() : "";
  if (!config.cyclone_xml.empty()) {
    if (!xml.empty()) xml += ',';
    xml += config.cyclone_xml;
  }
  return xml;
}

}  // namespace pinblast::dds
