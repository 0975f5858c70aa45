#include "fala/experiment/session_texts.h"

namespace fala::experiment {

std::string fillIn(std::string text, const std::string& name, const std::string& value) {
  const std::string field = "{" + name + "}";
  for (size_t at = text.find(field); at != std::string::npos; at = text.find(field, at + value.size()))
    text.replace(at, field.size(), value);
  return text;
}

namespace {

void subjectPtBr(WindowTexts& t) {
  t.instructionsTitle = "Instruções";
  t.instructions =
      "Você vai ouvir a frase \"{carrier} ...\" seguida de uma palavra sem sentido.\n\n"
      "Depois de cada frase, escolha no painel à direita a palavra que você ouviu\n"
      "(clique no botão ou pressione a tecla indicada nele).\n\n"
      "Se estiver em dúvida, arrisque. Escolha \"{none}\" somente se não tiver\n"
      "nenhuma ideia ou se ouviu algo que não está na lista.\n\n"
      "Pressione Enter para começar.";
  t.practiceDoneTitle = "Fim do treino";
  t.practiceDone = "O teste vai começar. As respostas agora contam.\n\nPressione Enter para continuar.";
  t.practiceCorrect = "Certo!";
  t.practiceWrong = "A palavra era {answer}.";
  t.breakTitle = "Pausa";
  t.breakText = "Descanse um pouco.\n\nPressione Enter quando quiser continuar.";
  t.endTitle = "Fim";
  t.end = "Obrigado pela sua participação!\n\nPressione Enter para fechar.";
  t.pausedTitle = "Pausado";
  t.paused = "Aguarde o responsável pelo teste.";
  t.practiceProgress = "Treino {i} de {n}";
  t.trialProgress = "Estímulo {i} de {n}";
  t.replayButton = "Espaço   Ouvir de novo";
}

void subjectEn(WindowTexts& t) {
  t.instructionsTitle = "Instructions";
  t.instructions =
      "You will hear the phrase \"{carrier} ...\" followed by a nonsense word.\n\n"
      "After each phrase, choose the word you heard in the panel on the right\n"
      "(click its button or press the key shown on it).\n\n"
      "When in doubt, guess. Choose \"{none}\" only if you have no idea at all\n"
      "or heard something that is not in the list.\n\n"
      "Press Enter to begin.";
  t.practiceDoneTitle = "End of practice";
  t.practiceDone = "The test begins now. From here on the answers count.\n\nPress Enter to continue.";
  t.practiceCorrect = "Right!";
  t.practiceWrong = "The word was {answer}.";
  t.breakTitle = "Break";
  t.breakText = "Take a short rest.\n\nPress Enter when you want to go on.";
  t.endTitle = "The end";
  t.end = "Thank you for taking part!\n\nPress Enter to close.";
  t.pausedTitle = "Paused";
  t.paused = "Please wait for the experimenter.";
  t.practiceProgress = "Practice {i} of {n}";
  t.trialProgress = "Trial {i} of {n}";
  t.replayButton = "Space   Listen again";
}

void operatorPtBr(WindowTexts& t) {
  t.operatorKeys =
      "Operador: F9 pausa/continua   F10 interrompe (F10 ou S confirma, Esc volta)   Ctrl+Z desfaz a última "
      "resposta (se o protocolo permitir)";
  t.pausedOperator = "(Operador: F9 continua.)";
  t.confirmAbortTitle = "Interromper a sessão?";
  t.confirmAbort =
      "Todas as respostas dadas até agora ficam salvas.\n\nF10 ou S: interromper    Esc ou N: voltar";
  t.abortedTitle = "Sessão interrompida";
  t.aborted = "Todas as respostas estão salvas.";
  t.checkingTitle = "Verificando os estímulos";
  t.checking = "{done} de {total} arquivos conferidos com o manifesto";
  t.refusedTitle = "Sessão interrompida: um estímulo mudou";
  t.confirmKey = 'S';
}

void operatorEn(WindowTexts& t) {
  t.operatorKeys =
      "Operator: F9 pause/resume   F10 abort (F10 or Y confirms, Esc cancels)   Ctrl+Z undo the last answer "
      "(when the protocol allows it)";
  t.pausedOperator = "(Operator: F9 resumes.)";
  t.confirmAbortTitle = "Abort the session?";
  t.confirmAbort = "Every answer given so far is kept.\n\nF10 or Y: abort    Esc or N: go back";
  t.abortedTitle = "Session aborted";
  t.aborted = "All answers are saved.";
  t.checkingTitle = "Checking the stimuli";
  t.checking = "{done} of {total} files checked against the manifest";
  t.refusedTitle = "Session stopped: a stimulus changed";
  t.confirmKey = 'Y';
}

}  // namespace

WindowTexts windowTexts(const stimuli::Protocol& p) {
  WindowTexts t;
  const stimuli::TextSettings& x = p.texts;
  if (x.language == "en")
    subjectEn(t);
  else
    subjectPtBr(t);
  if (x.operatorLanguage == "en")
    operatorEn(t);
  else
    operatorPtBr(t);
  auto use = [](std::string& slot, const std::string& given) {
    if (!given.empty()) slot = given;
  };
  use(t.instructions, x.instructions);
  use(t.practiceDone, x.practiceDone);
  use(t.practiceCorrect, x.practiceCorrect);
  use(t.practiceWrong, x.practiceWrong);
  use(t.breakText, x.breakText);
  use(t.end, x.end);
  t.instructions = fillIn(fillIn(t.instructions, "carrier", p.carrier.text), "none", p.session.noneLabel);
  return t;
}

}  // namespace fala::experiment
