"""fsmlang: FSP specifications of robot behaviour assemblages, verified and compiled.

The pipeline, one direction::

    text --parse--> AST --elaborate--> LTS --compose--> composite LTS --analyse--> findings
                                         \\--compile--> Controller --bind--> simulator
"""

__version__ = "0.1.0"
