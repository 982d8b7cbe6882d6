"""Studies: the worst Y/Q, |sum Y| and Y1 over the speeds against one or two swept inputs
(``study``: the swept inputs, the result and the lines that say it), computed in steps
(``run``), and the radius x speed heat map (``maps``). docs/study.md."""
