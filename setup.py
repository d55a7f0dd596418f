"""The optional compiled parser: the LALR driver _cparse.pyx, the one accelerator beside lark's parser.

Without Cython or a C compiler the extension is skipped (optional) and lark's parser runs alone, the
pure configuration (fsmlang.syntax.parser.accelerator is None); tests/syntax/test_fastparse.py
fails then, so a build failure cannot pass unnoticed where the tests run.
"""

from setuptools import Extension, setup


def _extensions() -> list:
    try:
        from Cython.Build import cythonize
    except ImportError:  # no Cython: lark's parser alone
        return []
    ext = Extension("fsmlang.syntax._cparse", ["fsmlang/syntax/_cparse.pyx"], optional=True)
    return cythonize([ext], language_level=3, quiet=True)


setup(ext_modules=_extensions())
