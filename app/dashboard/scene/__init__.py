"""The 3D view: the quarter car's meshes (``geometry.py``), its scene nodes
(``quarter_car.py``), the tab's two cars (``cars.py``) and the thread that animates them
(``animator.py``)."""
