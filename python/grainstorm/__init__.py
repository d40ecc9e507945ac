"""grainstorm: a Python client of the grainstormd job server (docs/python.md)."""

from .client import Client, JobFailed, RpcError

__all__ = ["Client", "JobFailed", "RpcError"]
__version__ = "0.1.0"
