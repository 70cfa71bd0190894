"""The resistance laws: one module per law (what the law is, a
:class:`~model.timedomain.laws.spec.LawSpec`) and their registry,
:mod:`model.timedomain.laws.registry`. Adding a law: docs/adding-a-law.md.

This package file imports nothing: import the modules themselves."""
