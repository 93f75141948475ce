"""What check_protocol.py and check_page.py share: the ok/FAIL line per check and a free loopback port."""
import socket

failed = []  # the checks that did not hold, in order (the scripts exit 1 when it is not empty)


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what, flush=True)
    if not ok:
        failed.append(what)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port
