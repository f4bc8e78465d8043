"""`--ray ADDRESS`: a cluster that does not answer is one line in seconds, on real sockets
(Ray's own connect retries for minutes, a warning every few seconds)."""

from __future__ import annotations

import socket

import pytest

from mazelab.errors import ConfigError
from mazelab.study.executors import check_reachable


def test_a_listening_head_passes_and_is_really_asked() -> None:
    with socket.create_server(("127.0.0.1", 0)) as server:
        server.settimeout(2.0)
        port = server.getsockname()[1]
        for address in (f"127.0.0.1:{port}", f"ray://127.0.0.1:{port}"):
            check_reachable(address, timeout_s=2.0)
            asked, _ = server.accept()  # the check connected to the head: it did not guess
            asked.close()


def test_a_closed_port_is_one_line_naming_ray() -> None:
    with socket.create_server(("127.0.0.1", 0)) as server:
        port = server.getsockname()[1]
    with pytest.raises(ConfigError) as raised:  # the server is closed: nothing listens there
        check_reachable(f"127.0.0.1:{port}", timeout_s=2.0)
    assert raised.value.field == "--ray"
    assert f"no Ray cluster answers at 127.0.0.1:{port}" in str(raised.value)
    assert "\n" not in str(raised.value)


@pytest.mark.parametrize("address", ["garbage", "host:", ":1234", "ray://host:port"])
def test_what_is_not_an_address_is_refused(address: str) -> None:
    with pytest.raises(ConfigError, match="is not a cluster address"):
        check_reachable(address, timeout_s=0.5)


def test_auto_is_left_to_ray(monkeypatch: pytest.MonkeyPatch) -> None:
    def no_socket(*args: object, **kwargs: object) -> None:
        raise AssertionError("check_reachable opened a socket for 'auto'")

    monkeypatch.setattr("mazelab.study.executors.socket.create_connection", no_socket)
    check_reachable("auto", timeout_s=0.1)  # Ray finds the cluster of this machine itself
