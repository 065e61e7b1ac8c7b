%YAML:1.0
M1: !!otrix
   rows: 3
   cols: 3
   dt: d6e»01, -Ò.121421e6-33 ]
