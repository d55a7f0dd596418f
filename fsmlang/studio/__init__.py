"""fsmlang studio: the edit-check-draw-animate-simulate workflow as a local web application.

`fsmlang studio [PATH]` serves the page in `static/` from `server.py` (Starlette on uvicorn); what
the page asks for is answered by `analysis.py` (the project's public functions, shaped as JSON), long
work runs in killable worker processes (`jobs.py`), and files are read and written only under PATH
(`workspace.py`).
"""
