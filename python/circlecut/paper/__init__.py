"""The paper reproduced: its shapes (``shapes``), every figure redrawn (``gallery``, needs
``circlecut[plot]``), every claim measured (``findings``), and the bundled demo (``demo``). Built on
the public API like any user's code; nothing of the library imports it."""
