#include "fsw/can/signal.hpp"

namespace spinhold::can {

const char* to_string(CodecError e) {
  switch (e) {
    case CodecError::kNone: return "none";
    case CodecError::kNotFinite: return "not finite";
    case CodecError::kOutOfRange: return "out of range";
    case CodecError::kWrongId: return "wrong identifier";
    case CodecError::kWrongLength: return "wrong length";
    case CodecError::kWrongFormat: return "wrong frame format";
  }
  return "?";
}

}  // namespace spinhold::can
