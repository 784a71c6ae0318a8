#pragma once
// The MCAP schemas of coflow's types: the project's IDL (idl/*.idl, embedded at configure
// time), encoding "omgidl", which Foxglove and Lichtblick decode together with the "cdr"
// message encoding. An omgidl schema is one self-contained text, so a type's file comes
// with what it includes, each file once, includes first, the #include lines dropped.

#include <map>
#include <string>

namespace coflow::record {

inline constexpr const char* kSchemaEncoding = "omgidl";
inline constexpr const char* kMessageEncoding = "cdr";

using IdlFiles = std::map<std::string, std::string>;  // file name ("clock.idl") -> text

// The embedded copy of idl/*.idl.
const IdlFiles& coflow_idl_files();
// The schema text of `type_name` ("coflow::msg::Clock"): the file that defines its struct,
// flattened. "" when no file defines it. Pure.
std::string flattened_idl(const IdlFiles& files, const std::string& type_name);

}  // namespace coflow::record
