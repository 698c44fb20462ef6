"""Infrastructure written once, for every command: bad input (``errors``), the output rules and atomic files
(``outputs``), the process pool (``pool``) and signal handling (``signals``)."""
