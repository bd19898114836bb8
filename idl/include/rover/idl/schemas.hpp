#pragma once
// The IDL text of the wire contract, embedded at build time, for tools that must
// describe types without DDS type objects: the MCAP recorder writes it as the
// `omgidl` schema (self-contained IDL, no preprocessor directives) of each type.
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rover::idl {

namespace detail {
struct EmbeddedIdl {
  const char* file_name;
  const char* text;
};
extern const EmbeddedIdl kEmbeddedIdl[];
extern const std::size_t kEmbeddedIdlCount;
}  // namespace detail

struct Schema {
  std::string name;      ///< fully scoped type name without a leading "::"
  std::string encoding;  ///< "omgidl"
  std::string text;      ///< the IDL file that defines it, verbatim
  std::string file_name;
};

/// The schema of a type by its DDS type name ("rover::msg::VehicleState",
/// "geometry_msgs::msg::dds_::Twist_"); a leading "::" is accepted and dropped.
/// nullopt for a type the contract does not define.
[[nodiscard]] std::optional<Schema> SchemaForType(std::string_view type_name);

/// Every struct defined by the contract, by fully scoped name.
[[nodiscard]] std::vector<std::string> KnownTypeNames();

/// Fully scoped names of the structs in one IDL text (modules and structs only;
/// the contract's files use no other scoping constructs).
[[nodiscard]] std::vector<std::string> StructNamesInIdl(std::string_view idl_text);

}  // namespace rover::idl
