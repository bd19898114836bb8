#include "rover/input/command.hpp"

namespace rover::input {

std::string_view ToString(EstopAction action) {
  switch (action) {
    case EstopAction::kNone: return "none";
    case EstopAction::kEngage: return "engage";
    case EstopAction::kClear: return "clear";
  }
  return "unknown";
}

}  // namespace rover::input
