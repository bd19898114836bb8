#pragma once
// Reading the keystore's security documents (internal): the grant of one subject in a
// permissions document. Writing them is public (GovernanceXml, PermissionsXml).
#include <cstdint>
#include <optional>
#include <string>

#include "rover/security/keystore.hpp"

namespace rover::security {

/// The grant for `subject` (RFC 2253 text, compared without spaces and case) in a
/// permissions XML, rules in document order; nullopt when it has none.
[[nodiscard]] std::optional<Grant> FindGrant(const std::string& permissions_xml, const std::string& subject);

/// Why the grant for `subject` (RFC 2253 text) in the permissions XML cannot be used
/// at `now_unix_s`: no such grant, unreadable or out-of-window validity dates; ""
/// when it can.
[[nodiscard]] std::string GrantProblem(const std::string& permissions_xml, const std::string& subject,
                                       int64_t now_unix_s);

}  // namespace rover::security
