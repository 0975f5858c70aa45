// The texts of the session window (docs/session-gui.md, "Texts"): the
// subject's in the protocol's [texts] language (pt-BR by default) or as the
// protocol writes them, the operator's all in one language.
#pragma once

#include <string>

#include "fala/stimuli/protocol.h"

namespace fala::experiment {

struct WindowTexts {
  // The subject's screens.
  std::string instructionsTitle, instructions;
  std::string practiceDoneTitle, practiceDone;
  std::string practiceCorrect, practiceWrong;  ///< practiceWrong holds "{answer}"
  std::string breakTitle, breakText;
  std::string endTitle, end;
  std::string pausedTitle, paused;              ///< what the subject reads while the operator pauses
  std::string practiceProgress, trialProgress;  ///< with "{i}" and "{n}"
  std::string replayButton;                     ///< its key first
  // The operator's.
  std::string operatorKeys;    ///< the line of operator keys
  std::string pausedOperator;  ///< added to the pause screen
  std::string confirmAbortTitle, confirmAbort;
  std::string abortedTitle, aborted;
  std::string checkingTitle, checking;  ///< checking: with "{done}" and "{total}"
  std::string refusedTitle;
  char confirmKey = 'Y';  ///< the letter that confirms an abort besides F10 (pt-BR: S, "sim")
};

/// The texts of a protocol's session.
WindowTexts windowTexts(const stimuli::Protocol& protocol);

/// `text` with every "{name}" replaced by `value`.
std::string fillIn(std::string text, const std::string& name, const std::string& value);

}  // namespace fala::experiment
