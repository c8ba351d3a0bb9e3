#include "fsw/can/e2e_p01.hpp"

namespace spinhold::can {

const char* to_string(E2eStatus s) {
  switch (s) {
    case E2eStatus::kOk: return "OK";
    case E2eStatus::kNoNewData: return "NONEWDATA";
    case E2eStatus::kWrongCrc: return "WRONGCRC";
    case E2eStatus::kSync: return "SYNC";
    case E2eStatus::kInitial: return "INITIAL";
    case E2eStatus::kRepeated: return "REPEATED";
    case E2eStatus::kOkSomeLost: return "OKSOMELOST";
    case E2eStatus::kWrongSequence: return "WRONGSEQUENCE";
    case E2eStatus::kBadArgument: return "BADARGUMENT";
  }
  return "?";
}

}  // namespace spinhold::can
