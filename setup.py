"""Only here for cffi: the C backend (generated/c/hugtot.c) is compiled at package build time."""
from setuptools import setup

setup(cffi_modules=["src/hugtot/_build_cffi.py:ffibuilder"])
