/**
 * @file
 * JSON files of a run (summary.json) through jsoncpp: one place for the
 * format (two-space indentation, "key": value, ten significant digits).
 */
#ifndef shatter_output_json_h
#define shatter_output_json_h

#include <json/json.h>

#include <string>

namespace shatter
{
  namespace Output
  {
    /** @p value as the text of a JSON file (keys in alphabetical order). */
    std::string
    json_text(const Json::Value &value);

    /** Parse the JSON file @p file; throws std::runtime_error naming it. */
    Json::Value
    read_json(const std::string &file);
  } // namespace Output
} // namespace shatter

#endif
