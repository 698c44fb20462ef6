"""Playing games: the tick loop (``game``) and round-robin tournaments of scripted teams (``tournament``)."""
