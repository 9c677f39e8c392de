#include <shatter/output/json.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>

using namespace dealii;

namespace shatter
{
  namespace Output
  {
    std::string
    json_text(const Json::Value &value)
    {
      Json::StreamWriterBuilder builder;
      builder["indentation"] = "  ";
      // ": " between a key and its value (what scripts/ grep for).
      builder["enableYAMLCompatibility"] = true;
      builder["precision"]               = 10;
      builder["precisionType"]           = "significant";
      std::ostringstream out;
      std::unique_ptr<Json::StreamWriter>(builder.newStreamWriter())
        ->write(value, &out);
      out << '\n';
      return out.str();
    }

    Json::Value
    read_json(const std::string &file)
    {
      std::ifstream in(file);
      if (!in)
        throw std::runtime_error("cannot read '" + file + "'");
      Json::CharReaderBuilder builder;
      Json::Value             value;
      std::string             errors;
      if (!Json::parseFromStream(builder, in, &value, &errors))
        throw std::runtime_error("'" + file + "' is not valid JSON: " + errors);
      return value;
    }
  } // namespace Output
} // namespace shatter
