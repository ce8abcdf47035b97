// Minimal `--key value` command-line parsing for the firmware_sim programs: unknown keys and
// malformed values are reported with the key's name and exit code 2.
#pragma once

#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace bmds::fw::cli {

class Args {
 public:
  Args(int argc, char** argv, std::set<std::string> known, const char* usage)
      : program_(argv[0]), usage_(usage) {
    for (int i = 1; i < argc; ++i) {
      const std::string key = argv[i];
      if (key == "--help" || key == "-h") {
        std::printf("%s", usage);
        std::exit(0);
      }
      if (key.rfind("--", 0) != 0 || known.count(key.substr(2)) == 0) die("unknown option " + key);
      if (i + 1 >= argc) die("option " + key + " needs a value");
      values_[key.substr(2)] = argv[++i];
    }
  }
  [[noreturn]] void die(const std::string& message) const {
    std::fprintf(stderr, "%s: %s\n%s", program_.c_str(), message.c_str(), usage_);
    std::exit(2);
  }
  bool has(const std::string& key) const { return values_.count(key) != 0; }
  std::string text(const std::string& key, const std::string& fallback) const {
    auto it = values_.find(key);
    return it == values_.end() ? fallback : it->second;
  }
  double number(const std::string& key, double fallback) const {
    auto it = values_.find(key);
    if (it == values_.end()) return fallback;
    char* end = nullptr;
    const double v = std::strtod(it->second.c_str(), &end);
    if (end == it->second.c_str() || *end != '\0' || !(v - v == 0.0))
      die("--" + key + ": not a finite number: '" + it->second + "'");
    return v;
  }
  std::vector<double> numbers(const std::string& key, std::size_t count) const {
    std::vector<double> out;
    const std::string s = text(key, "");
    std::size_t pos = 0;
    while (pos <= s.size() && !s.empty()) {
      const std::size_t comma = s.find(',', pos);
      const std::string item =
          s.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
      char* end = nullptr;
      const double v = std::strtod(item.c_str(), &end);
      if (item.empty() || *end != '\0' || !(v - v == 0.0))
        die("--" + key + ": item " + std::to_string(out.size() + 1) + " is not a number: '" + item +
            "'");
      out.push_back(v);
      if (comma == std::string::npos) break;
      pos = comma + 1;
    }
    if (out.size() != count)
      die("--" + key + ": expected " + std::to_string(count) + " comma-separated numbers, got " +
          std::to_string(out.size()));
    return out;
  }

 private:
  std::string program_;
  const char* usage_;
  std::map<std::string, std::string> values_;
};

}  // namespace bmds::fw::cli
