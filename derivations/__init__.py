"""hugtot derivations: SymPy re-derivation of every segment, junction and the SMC.

``python -m derivations check`` runs every substitution check,
``python -m derivations audit`` prints the LaTeX audit (``--out FILE --pdf`` writes and compiles it),
``python -m derivations derive`` regenerates ``generated/``.
"""
