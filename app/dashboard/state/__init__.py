"""A tab's state: the frozen snapshot, its intents and rules (``tab.py``) and its one owner
(``owner.py``). No GUI handle, no thread."""
