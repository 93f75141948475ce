#!/usr/bin/env python3
"""`vf2ctl sign` accepts exactly what `vf2ctl validate` accepts (#15 point 9): every shipped configuration in
config/ (and config/examples/) is validated, then signed --unsigned, with --key, and with --map; a configuration
validate accepts must sign (an unpinned map stays unpinned unless --map pins it), one it refuses must be refused
by sign with the same error lines and a sentence saying what to do.

Usage: check_sign_shipped.py VF2CTL VF2MAP CONFIG_DIR WORKDIR
"""
import glob
import os
import shutil
import subprocess
import sys

vf2ctl, vf2map, config_dir, work = sys.argv[1:5]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)


def run(*args):
    p = subprocess.run(list(args), capture_output=True, text=True)
    return p.returncode, p.stdout, p.stderr


def errors_of(text):
    return [l for l in text.splitlines() if l.startswith("error: ")]


rc, out, err = run(vf2ctl, "keygen", "--out", os.path.join(work, "k"))
assert rc == 0, (out, err)
key, pub = os.path.join(work, "k.key"), os.path.join(work, "k.pub")
scene = os.path.join(work, "scene.vf2map")
rc, out, err = run(vf2map, "gen", "--points", "2000", "--seed", "5", "--out", scene)
assert rc == 0, (out, err)
scene_hash = out.strip().rsplit("hash ", 1)[1]

configs = sorted(glob.glob(os.path.join(config_dir, "*.toml")) + glob.glob(os.path.join(config_dir, "examples", "*.toml")))
assert len(configs) >= 4, configs
signed = refused = 0
for i, cfg in enumerate(configs):
    vrc, vout, verr = run(vf2ctl, "validate", cfg)
    assert vrc in (0, 1), (cfg, vrc, vout, verr)
    for mode, extra in (("unsigned", ["--unsigned"]), ("key", ["--key", key]), ("map", ["--key", key, "--map", scene])):
        bundle = os.path.join(work, f"{i}-{mode}.vf2b")
        rc, out, err = run(vf2ctl, "sign", cfg, *extra, "-o", bundle)
        if vrc == 0:
            assert rc == 0, f"validate accepts {cfg} but sign {mode} refuses it:\n{out}{err}"
            if mode == "map":
                assert out.endswith(f", map {scene_hash}\n"), (cfg, out)  # --map pins the map
                rc2, out2, err2 = run(vf2ctl, "verify", bundle, "--pub", pub, "--map", scene)
                assert rc2 == 0, (cfg, out2, err2)
            else:
                assert out.endswith(", map not pinned (any map is accepted; --map FILE pins one)\n"), (cfg, out)
            signed += 1
        else:
            assert rc == 1, (cfg, mode, rc, out, err)
            assert not os.path.exists(bundle), bundle
            want = errors_of(vout)
            assert want and errors_of(err) == want, f"sign and validate disagree on {cfg}:\n{vout}\n---\n{err}"
            last = err.splitlines()[-1]
            more = " --map " + scene if mode == "map" else ""
            assert last == (f"vf2ctl sign: {cfg}: {len(want)} error(s), nothing written; fix them "
                            f"(`vf2ctl validate {cfg}{more}` lists the same)"), last
            refused += 1
assert signed >= 9 and refused >= 3, (signed, refused)  # sim, bridge_pc, vm6083 sign; the example is refused

# A pinned map.hash that is not the map given: refused, by the validator's message.
pinned = os.path.join(work, "pinned.toml")
with open(pinned, "w") as f:
    f.write('[map]\nhash = "blake2b-256:' + "0" * 64 + '"\n')
rc, out, err = run(vf2ctl, "sign", pinned, "--unsigned", "--map", scene, "-o", os.path.join(work, "p.vf2b"))
assert rc == 1, (out, err)
assert f"key 'map.hash' = \"blake2b-256:{'0' * 64}\": is not the hash of {scene} ({scene_hash})" in err, err
print(f"sign: {signed} bundles from configurations validate accepts, {refused} refusals agreeing with validate")
