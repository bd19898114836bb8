#include "rover/live/access.hpp"

#include <openssl/crypto.h>
#include <openssl/rand.h>

#include <array>
#include <cstdio>

namespace rover::live {
namespace {

// Equal strings, in time that depends only on their lengths (a wrong token must not
// reveal how much of it was right).
bool SameSecret(std::string_view a, std::string_view b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

std::string PercentDecoded(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '%' && i + 2 < text.size() && HexValue(text[i + 1]) >= 0 && HexValue(text[i + 2]) >= 0) {
      out.push_back(static_cast<char>(HexValue(text[i + 1]) * 16 + HexValue(text[i + 2])));
      i += 2;
    } else {
      out.push_back(text[i] == '+' ? ' ' : text[i]);
    }
  }
  return out;
}

}  // namespace

std::string QueryParameter(std::string_view resource, std::string_view name) {
  const std::size_t q = resource.find('?');
  if (q == std::string_view::npos) return "";
  std::string_view query = resource.substr(q + 1);
  query = query.substr(0, query.find('#'));
  while (!query.empty()) {
    const std::size_t amp = query.find('&');
    const std::string_view pair = query.substr(0, amp);
    const std::size_t eq = pair.find('=');
    if (pair.substr(0, eq) == name)
      return eq == std::string_view::npos ? "" : PercentDecoded(pair.substr(eq + 1));
    query = amp == std::string_view::npos ? std::string_view() : query.substr(amp + 1);
  }
  return "";
}

bool IsLoopbackOrigin(std::string_view origin) {
  std::string_view rest;
  if (origin.rfind("http://", 0) == 0) {
    rest = origin.substr(7);
  } else if (origin.rfind("https://", 0) == 0) {
    rest = origin.substr(8);
  } else {
    return false;
  }
  std::string_view host;
  if (!rest.empty() && rest.front() == '[') {
    host = rest.substr(0, rest.find(']') + 1);
  } else {
    host = rest.substr(0, rest.find(':'));
  }
  const std::string_view after = rest.substr(host.size());
  if (!after.empty() && after.front() != ':') return false;  // a path or junk after the host
  if (host == "localhost" || host == "[::1]") return true;
  if (host.rfind("127.", 0) != 0) return false;
  int dots = 0;
  for (const char c : host) {
    if (c == '.') {
      ++dots;
    } else if (c < '0' || c > '9') {
      return false;
    }
  }
  return dots == 3;
}

AccessDecision CheckHandshake(const AccessPolicy& policy, const HandshakeRequest& request) {
  if (!request.origin.empty() && !IsLoopbackOrigin(request.origin)) {
    bool listed = false;
    for (const auto& allowed : policy.allowed_origins)
      listed = listed || allowed == "*" || allowed == request.origin;
    if (!listed) return {403, "origin " + request.origin.substr(0, 200) + " not allowed (--allow-origin)"};
  }
  if (policy.token.empty()) return {};
  std::string given = QueryParameter(request.resource, "token");
  constexpr std::string_view kBearer = "Bearer ";
  if (given.empty() && request.authorization.rfind(kBearer, 0) == 0)
    given = request.authorization.substr(kBearer.size());
  if (given.empty()) return {401, "no token"};
  if (!SameSecret(given, policy.token)) return {401, "wrong token"};
  return {};
}

std::string NewAccessToken() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) return "";
  std::string hex;
  hex.reserve(bytes.size() * 2);
  for (const unsigned char b : bytes) {
    char pair[3];
    std::snprintf(pair, sizeof(pair), "%02x", b);
    hex += pair;
  }
  return hex;
}

}  // namespace rover::live
