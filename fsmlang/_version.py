"""The fsmlang release, in one place below every layer (reports, generated code and the CLI read it)."""

__version__ = "0.1.0"
