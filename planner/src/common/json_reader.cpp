#include "rearrange/common/json_reader.h"

#include <cmath>
#include <limits>
#include <set>
#include <vector>

#include "rearrange/common/file_io.h"

namespace rearrange {

namespace {

// Our formats nest a few levels; far deeper input would exhaust the stack of the recursive
// dump() that messages use, so it is rejected while parsing.
constexpr int kMaxDepth = 100;

}  // namespace

Json parseJson(const std::string& text, const std::string& what) {
  // Reading is strict, so a key given twice in one object (where nlohmann keeps the last) is an
  // error too: one set of keys per open object.
  std::vector<std::set<std::string>> keys;
  const auto check = [&](int depth, Json::parse_event_t event, Json& parsed) {
    if (depth > kMaxDepth)
      throw InputError(what + ": not valid JSON (nested deeper than " + std::to_string(kMaxDepth) + " levels)");
    using E = Json::parse_event_t;
    if (event == E::object_start) keys.emplace_back();
    if (event == E::object_end) keys.pop_back();
    if (event == E::key && !keys.back().insert(parsed.get<std::string>()).second)
      throw InputError(what + ": not valid JSON (key " + parsed.dump() + " appears twice in one object)");
    return true;
  };
  try {
    return Json::parse(text, check);
  } catch (const Json::exception& e) {
    // parse errors, and numbers out of double range such as 1e999
    throw InputError(what + ": not valid JSON (" + e.what() + ")");
  }
}

Json readJsonFile(const std::string& path) { return parseJson(readFile(path), path); }

std::string describeJson(const Json& value) {
  std::string s = value.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

void throwField(const std::string& path, const std::string& problem) {
  throw InputError(path + ": " + problem);
}

void throwFieldValue(const std::string& path, const std::string& problem, const Json& got) {
  throw InputError(path + ": " + problem + ", got " + describeJson(got));
}

double readFiniteNumber(const Json& value, const std::string& path) {
  if (!value.is_number()) throwFieldValue(path, "must be a number", value);
  const double x = value.get<double>();
  // values set in code may be non-finite (the parser itself rejects NaN and 1e999)
  if (!std::isfinite(x)) throwFieldValue(path, "must be finite", value);
  return x;
}

std::int64_t readInteger(const Json& value, const std::string& path) {
  if (value.is_number_integer()) {
    if (value.is_number_unsigned() &&
        value.get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
      throwFieldValue(path, "is too large", value);
    return value.get<std::int64_t>();
  }
  // Accept 3.0 but not 3.5 (some tools write every number as a float).
  if (value.is_number_float()) {
    const double x = value.get<double>();
    if (std::isfinite(x) && x == std::floor(x) && std::fabs(x) < 9.0e15)
      return static_cast<std::int64_t>(x);
  }
  throwFieldValue(path, "must be an integer", value);
}

std::string readString(const Json& value, const std::string& path) {
  if (!value.is_string()) throwFieldValue(path, "must be a string", value);
  return value.get<std::string>();
}

bool readBool(const Json& value, const std::string& path) {
  if (!value.is_boolean()) throwFieldValue(path, "must be true or false", value);
  return value.get<bool>();
}

JsonObjectReader::JsonObjectReader(const Json& value, std::string path)
    : value_(value), path_(std::move(path)) {
  if (!value_.is_object()) throwFieldValue(path_.empty() ? "(document)" : path_, "must be an object", value_);
}

std::string JsonObjectReader::fieldPath(const char* key) const {
  return path_.empty() ? std::string(key) : path_ + "." + key;
}

std::string JsonObjectReader::elementPath(const char* key, std::size_t index) const {
  return fieldPath(key) + "[" + std::to_string(index) + "]";
}

const Json& JsonObjectReader::required(const char* key) {
  seen_.insert(key);
  auto it = value_.find(key);
  if (it == value_.end()) throwField(fieldPath(key), "is missing");
  if (it->is_null()) throwField(fieldPath(key), "must not be null");
  return *it;
}

const Json* JsonObjectReader::optional(const char* key) {
  seen_.insert(key);
  auto it = value_.find(key);
  if (it == value_.end() || it->is_null()) return nullptr;
  return &*it;
}

void JsonObjectReader::finish() const {
  for (auto it = value_.begin(); it != value_.end(); ++it)
    if (!seen_.count(it.key())) throwField(fieldPath(it.key().c_str()), "unknown field");
}

const Json& requireArray(const Json& value, const std::string& path, long size) {
  if (!value.is_array()) throwFieldValue(path, "must be an array", value);
  if (size >= 0 && static_cast<long>(value.size()) != size)
    throwFieldValue(path, "must have " + std::to_string(size) + " elements", value);
  return value;
}

}  // namespace rearrange
