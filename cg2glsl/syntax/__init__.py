"""Cg syntax: lexer, LALR grammar, and the AST it builds."""
