# Control: thinking trials happen but show all-zero observations. Their rewards are still shown, so they
# tell what the unseeing actions are paid; thinking=blind hides those too.
mode: simulator
blank: true
