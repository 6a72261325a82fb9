# Tabletop family tests.
