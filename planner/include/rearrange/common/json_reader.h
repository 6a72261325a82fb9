#pragma once
// Strict JSON reading: every value is checked for type and range, every unknown field is
// rejected, and every error names the field's path and the offending value, e.g.
// "objects[3].radius: must be positive, got -0.1". Errors are InputError.
#include <cstdint>
#include <initializer_list>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "rearrange/common/input_error.h"

namespace rearrange {

// Ordered, so files keep their fields in the order we write them ("type" first).
using Json = nlohmann::ordered_json;

// Parse text; a syntax error becomes an InputError prefixed with `what` (usually the file name).
Json parseJson(const std::string& text, const std::string& what);
// Read and parse a file; unreadable files are InputErrors too.
Json readJsonFile(const std::string& path);

// Short rendering of a value for messages (long values are cut).
std::string describeJson(const Json& value);

[[noreturn]] void throwField(const std::string& path, const std::string& problem);
[[noreturn]] void throwFieldValue(const std::string& path, const std::string& problem,
                                  const Json& got);

// Scalar readers for a value at `path`.
double readFiniteNumber(const Json& value, const std::string& path);
std::int64_t readInteger(const Json& value, const std::string& path);
std::string readString(const Json& value, const std::string& path);
bool readBool(const Json& value, const std::string& path);

// A view of a JSON object that remembers which fields were read, so finish() can reject the
// rest. Use one per object level.
class JsonObjectReader {
 public:
  JsonObjectReader(const Json& value, std::string path);

  const Json& required(const char* key);
  const Json* optional(const char* key);  // nullptr when absent or null
  std::string fieldPath(const char* key) const;
  std::string elementPath(const char* key, std::size_t index) const;
  const std::string& path() const { return path_; }

  // Throws for the first field that was never asked for.
  void finish() const;

 private:
  const Json& value_;
  std::string path_;
  std::set<std::string> seen_;
};

// Checks that value is an array (of `size` elements when size >= 0).
const Json& requireArray(const Json& value, const std::string& path, long size = -1);

}  // namespace rearrange
