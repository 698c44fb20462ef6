"""The backends' pieces that need no cluster: the address check, the choice of backend, the atomic write."""

from __future__ import annotations

import socket

import pytest

from soccerlog.evolve.backends import LocalBackend, _check_address, make_backend
from soccerlog.infra.errors import UserError
from soccerlog.infra.outputs import atomic_write_bytes


def test_an_address_must_be_host_and_port():
    for address in ("nowhere", "host:", ":6379", "ray://host:port", "host:63x"):
        with pytest.raises(UserError) as e:
            _check_address(address)
        assert str(e.value) == (
            f"--ray {address!r}: give host:port (or ray://host:port), or 'local' for an in-process cluster"
        )
    _check_address("local")
    _check_address("auto")


def test_an_address_where_nothing_listens_is_refused_at_once():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]  # free again when the block ends: nothing listens there
    for address in (f"127.0.0.1:{port}", f"ray://127.0.0.1:{port}"):
        with pytest.raises(UserError, match=rf"^--ray {address}: no Ray cluster answers there \(Connection refused\)$"):
            _check_address(address)


def test_an_address_where_something_listens_passes():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        _check_address(f"127.0.0.1:{s.getsockname()[1]}")
        _check_address(f"ray://127.0.0.1:{s.getsockname()[1]}")


def test_local_backend_without_an_address_and_ray_with_one():
    backend = make_backend(3, None)
    assert isinstance(backend, LocalBackend) and backend.workers == 3
    backend.close()
    with pytest.raises(UserError, match="^--ray 'nowhere': give host:port"):
        make_backend(3, "nowhere")  # a Ray backend, whose address is checked first


def test_an_atomic_write_leaves_no_temporary(tmp_path):
    path = tmp_path / "i01-train.mcap"  # how the Ray backend lands a worker's files (in folders it makes)
    atomic_write_bytes(path, b"abc")
    atomic_write_bytes(path, b"defg")
    assert path.read_bytes() == b"defg" and sorted(p.name for p in path.parent.iterdir()) == ["i01-train.mcap"]
