"""The dashboard room: the viser web app of ``emd-lab serve``, one session per browser tab.

Its subpackages are layers; imports run one way, from a layer to the layers below it, never
sideways or up (``tests/test_architecture.py`` checks it), lowest first:

1. ``compute/`` — what a tab computes, no GUI: the model calls (``pipeline.py``), the cache of
   reduced runs, the server's simulation budget, the pin's runs, the laws it simulates;
2. ``state/`` — the tab's frozen state, its intents and rules (``tab.py``) and its one owner
   (``owner.py``); no GUI handle, no thread;
3. ``figures/`` — the plots and the readout of a result, pure functions of ``compute``'s
   outputs; ``scene/`` — the 3D cars and the thread that animates them (the same layer: neither
   imports the other);
4. ``panels/`` — the main panel's components (controls, files, animation, pin), each building
   its widgets beside its callbacks, which hand intents to the owner;
5. ``sidetabs/`` — Paper, Explore, Strategies and About; a side tab imports no other side tab
   (the two study tabs share ``engine_job.py``);
6. ``spine/`` — the server, one session per browser tab assembling the components, the
   layout, the coalescing worker and its staged recompute, and the one writer of the page
   (``page.py``) with the plan of what to send (``plan.py``).

The rest of ``app/`` enters the dashboard by ``spine/server.py`` only.
"""
