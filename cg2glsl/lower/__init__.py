"""The lowering pass: a checked program -> the operations a target does, decided once (lower.py)."""
