#pragma once
// A strict reader of Prometheus' text exposition format (version 0.0.4), for the metrics tests:
// every line is parsed (names, label sets with escapes, values including +Inf, optional
// timestamps), every sample must belong to a family declared by a # TYPE line before it, and a
// histogram's buckets must be cumulative and end in +Inf equal to its _count.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <map>
#include <regex>
#include <sstream>
#include <string>

namespace tessera::node::testing {

struct Exposition {
  // By name and labels in the canonical form `name{a="x",b="y"}` (labels sorted, no spaces);
  // a sample without labels is just `name`.
  std::map<std::string, double> samples;
  std::map<std::string, std::string> types;  // family name -> counter, gauge, histogram, ...

  double at(const std::string& key) const {
    auto it = samples.find(key);
    EXPECT_NE(it, samples.end()) << "no sample " << key;
    return it == samples.end() ? std::nan("") : it->second;
  }
};

namespace detail {

inline bool validName(const std::string& name) {
  static const std::regex pattern("[a-zA-Z_:][a-zA-Z0-9_:]*");
  return std::regex_match(name, pattern);
}

// The family a sample belongs to: a histogram's _bucket, _sum and _count fold into it.
inline std::string familyOf(const std::string& sample,
                            const std::map<std::string, std::string>& types) {
  for (const char* suffix : {"_bucket", "_sum", "_count"}) {
    const std::string s(suffix);
    if (sample.size() > s.size() && sample.compare(sample.size() - s.size(), s.size(), s) == 0) {
      const std::string base = sample.substr(0, sample.size() - s.size());
      auto it = types.find(base);
      if (it != types.end() && (it->second == "histogram" || it->second == "summary")) return base;
    }
  }
  return sample;
}

inline double parseValue(const std::string& text, const std::string& line) {
  if (text == "+Inf") return INFINITY;
  if (text == "-Inf") return -INFINITY;
  if (text == "NaN") return NAN;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  EXPECT_TRUE(!text.empty() && end == text.c_str() + text.size()) << "bad value in: " << line;
  return value;
}

}  // namespace detail

inline Exposition parseExposition(const std::string& text) {
  Exposition result;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::istringstream words(line);
      std::string hash, keyword, name, rest;
      words >> hash >> keyword >> name;
      if (keyword == "TYPE") {
        words >> rest;
        EXPECT_TRUE(rest == "counter" || rest == "gauge" || rest == "histogram" ||
                    rest == "summary" || rest == "untyped")
            << line;
        EXPECT_TRUE(detail::validName(name)) << line;
        EXPECT_FALSE(result.types.count(name)) << "family declared twice: " << line;
        result.types[name] = rest;
      } else {
        EXPECT_EQ(keyword, "HELP") << line;
      }
      continue;
    }
    size_t i = 0;
    while (i < line.size() && line[i] != '{' && line[i] != ' ') ++i;
    const std::string name = line.substr(0, i);
    EXPECT_TRUE(detail::validName(name)) << line;
    std::map<std::string, std::string> labels;
    if (i < line.size() && line[i] == '{') {
      ++i;
      while (i < line.size() && line[i] != '}') {
        const size_t equals = line.find('=', i);
        EXPECT_NE(equals, std::string::npos) << line;
        if (equals == std::string::npos || equals + 1 >= line.size() || line[equals + 1] != '"') {
          ADD_FAILURE() << "bad label in: " << line;
          return result;
        }
        const std::string label = line.substr(i, equals - i);
        EXPECT_TRUE(detail::validName(label)) << line;
        std::string value;
        size_t j = equals + 2;
        for (; j < line.size() && line[j] != '"'; ++j) {
          if (line[j] == '\\' && j + 1 < line.size()) {
            ++j;
            value += line[j] == 'n' ? '\n' : line[j];
          } else {
            value += line[j];
          }
        }
        if (j >= line.size()) {
          ADD_FAILURE() << "unterminated label in: " << line;
          return result;
        }
        EXPECT_FALSE(labels.count(label)) << line;
        labels[label] = value;
        i = j + 1;
        if (i < line.size() && line[i] == ',') ++i;
      }
      if (i >= line.size()) {
        ADD_FAILURE() << "unterminated labels in: " << line;
        return result;
      }
      ++i;  // '}'
    }
    std::istringstream rest(line.substr(i));
    std::string value, timestamp, extra;
    rest >> value >> timestamp >> extra;
    EXPECT_TRUE(extra.empty()) << line;
    if (!timestamp.empty()) {
      EXPECT_EQ(timestamp.find_first_not_of("-0123456789"), std::string::npos) << line;
    }
    const std::string family = detail::familyOf(name, result.types);
    EXPECT_TRUE(result.types.count(family)) << "sample before its # TYPE: " << line;
    std::string key = name;
    if (!labels.empty()) {
      key += '{';
      bool first = true;
      for (const auto& [label, labelValue] : labels) {
        key += (first ? "" : ",") + label + "=\"" + labelValue + "\"";
        first = false;
      }
      key += '}';
    }
    EXPECT_FALSE(result.samples.count(key)) << "sample twice: " << line;
    result.samples[key] = detail::parseValue(value, line);
  }
  // Histograms: cumulative buckets, the last one +Inf and equal to _count.
  for (const auto& [family, type] : result.types) {
    if (type != "histogram") continue;
    std::map<double, double> buckets;
    const std::string prefix = family + "_bucket{le=\"";
    for (const auto& [key, value] : result.samples)
      if (key.rfind(prefix, 0) == 0)
        buckets[detail::parseValue(key.substr(prefix.size(), key.size() - prefix.size() - 2),
                                   key)] = value;
    EXPECT_FALSE(buckets.empty()) << family;
    if (buckets.empty()) continue;
    double previous = 0;
    for (const auto& [bound, count] : buckets) {
      EXPECT_GE(count, previous) << family << " bucket le=" << bound << " is not cumulative";
      previous = count;
    }
    EXPECT_TRUE(std::isinf(buckets.rbegin()->first)) << family << " has no +Inf bucket";
    EXPECT_EQ(buckets.rbegin()->second, result.at(family + "_count")) << family;
    EXPECT_TRUE(result.samples.count(family + "_sum")) << family;
  }
  return result;
}

}  // namespace tessera::node::testing
