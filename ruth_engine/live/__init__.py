"""The real-time pipeline, Qt-free: the paper's command, loader, display and sound threads
(Figure 2) on one animation clock, shared by the workbench's window and ``ruth live``.

- ``clock.py``: the animation clock; ``sound.py``, ``pulse.py``, ``portaudio.py``,
  ``output.py``: the sound thread, its sinks and the backend chosen;
- ``loader.py``: the loader thread; ``synthesiser.py``: its Festival child;
- ``commands.py``, ``protocol.py``: the command language and its JSON-lines replies;
- ``engine.py``: a live RUTH (command queue, loader, display, sound); ``server.py``: stdin
  and local sockets; ``client.py``: a Python client.
"""
