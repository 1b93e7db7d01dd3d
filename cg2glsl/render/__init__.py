"""Rendering: headless OpenGL harness (harness.py), NumPy reference renderer and image comparison."""
