"""`vf2hil mock-robot` on a pty for the commissioning tests (check_robot_commissioning.py,
check_falcon_commissioning.py): started with a link path under the test's folder, killed at exit if the test dies,
stopped with SIGTERM, after which it prints what crossed the line as JSON."""
import atexit
import json
import os
import signal
import subprocess
import time


class MockRobot:
    def __init__(self, vf2hil, work, name, *args):
        self.link = os.path.join(work, name)
        # --seconds: a mock never outlives the test, even when the test itself dies half-way.
        self.p = subprocess.Popen([vf2hil, "mock-robot", "--link", self.link, "--baud", "115200", "--seconds", "300", *args],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        atexit.register(lambda p=self.p: p.poll() is None and p.kill())
        for _ in range(100):
            if os.path.islink(self.link):
                break
            time.sleep(0.05)

    def stop(self):
        self.p.send_signal(signal.SIGTERM)
        out, _ = self.p.communicate(timeout=10)
        return json.loads(out)
