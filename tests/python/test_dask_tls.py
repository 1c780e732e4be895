"""Campaigns on a Dask cluster over TLS (docs/campaign.md §6): a scheduler and workers started
with the documented --tls-* options on 127.0.0.1, certificates made in the test by the
documented openssl commands, the campaign driven by `python -m crf.campaign --scheduler
tls://...` and compared with `crf campaign` byte for byte; a client with no certificate, or one
signed by another CA of the same name, is refused by the scheduler itself."""

import socket
import ssl
import subprocess
import time

import pytest

from crf import campaign

from campaign_support import Cluster, assert_same_files, campaign_cli, chunk_files, native_campaign

N, SEED, DURATION = 24, 2026, 20.0
LIMIT = 120  # s, for any one driver; a hung cluster fails the test instead of the run
ROLES = ("scheduler", "worker", "driver")
EC = ("-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:P-256", "-nodes")


def openssl(*args, cwd):
    subprocess.run(["openssl", *args], cwd=cwd, check=True, capture_output=True, timeout=30)


def make_ca(folder):
    """A CA and a key and certificate per role signed by it, as docs/campaign.md §6 makes
    them: {"ca": ca.pem, role: (role.pem, role.key)}."""
    folder.mkdir()
    openssl("req", "-x509", *EC, "-days", "365", "-subj", "/CN=crf campaign CA",
            "-keyout", "ca.key", "-out", "ca.pem", cwd=folder)
    pki = {"ca": folder / "ca.pem"}
    for role in ROLES:
        openssl("req", *EC, "-subj", f"/CN=crf {role}", "-keyout", f"{role}.key",
                "-out", f"{role}.csr", cwd=folder)
        openssl("x509", "-req", "-in", f"{role}.csr", "-CA", "ca.pem", "-CAkey", "ca.key",
                "-CAcreateserial", "-days", "365", "-out", f"{role}.pem", cwd=folder)
        pki[role] = (folder / f"{role}.pem", folder / f"{role}.key")
    return pki


@pytest.fixture(scope="module")
def pki(tmp_path_factory):
    return make_ca(tmp_path_factory.mktemp("pki") / "ca")


@pytest.fixture(scope="module")
def rogue(tmp_path_factory):
    """Another CA with the same name as the cluster's, and its certificates: only the
    signature tells them apart."""
    return make_ca(tmp_path_factory.mktemp("rogue") / "ca")


@pytest.fixture(scope="module")
def cluster(pki, tmp_path_factory):
    folder = tmp_path_factory.mktemp("cluster")
    c = Cluster(folder, tls={**pki, "client": pki["driver"]})
    yield c
    c.close()


def tls_options(ca, cert, key):
    return ("--tls-ca-file", str(ca), "--tls-cert", str(cert), "--tls-key", str(key))


def finish(proc, timeout=LIMIT):
    try:
        return proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        proc.kill()
        raise


def test_a_campaign_over_tls_is_the_native_one(pki, cluster, tmp_path):
    native = native_campaign(tmp_path / "native", N, SEED, DURATION)
    assert cluster.address.startswith("tls://127.0.0.1:")
    driver = campaign_cli(tmp_path / "out", N, SEED, DURATION, "--scheduler", cluster.address,
                          "--chunk", "4", *tls_options(pki["ca"], *pki["driver"]))
    out, err = finish(driver)
    assert driver.returncode == 0, err
    assert out == (native / "summary.md").read_text()
    assert "6 chunks: 0 on disk, 6 run" in err
    assert_same_files(native, tmp_path / "out")
    # The workers joined over TLS too: the scheduler lists them at tls:// addresses.
    from dask.distributed import Client

    with Client(cluster.address, security=cluster.security, timeout=30) as c:
        workers = list(c.scheduler_info()["workers"])
    assert len(workers) == 2 and all(w.startswith("tls://127.0.0.1:") for w in workers)


def handshake(address, ca, cert=None):
    """A bare TLS client that trusts `ca` and presents `cert` (a (certificate, key) pair, or
    none): the scheduler's first bytes, or the TLS error it ended the connection with."""
    host, port = address.removeprefix("tls://").rsplit(":", 1)
    ctx = ssl.create_default_context(cafile=str(ca))
    ctx.check_hostname = False  # Dask's certificates name no host (distributed.security)
    if cert:
        ctx.load_cert_chain(*map(str, cert))
    with socket.create_connection((host, int(port)), timeout=10) as raw:
        with ctx.wrap_socket(raw) as s:
            try:
                return s.recv(8)
            except ssl.SSLError as e:
                return e


def test_the_scheduler_refuses_a_client_without_a_valid_certificate(pki, rogue, cluster):
    # The same probe with the driver's certificate gets the scheduler's handshake message,
    # so a refusal below is the certificate's doing.
    assert isinstance(handshake(cluster.address, pki["ca"], pki["driver"]), bytes)
    none = handshake(cluster.address, pki["ca"])
    assert isinstance(none, ssl.SSLError) and "CERTIFICATE_REQUIRED" in str(none), none
    other = handshake(cluster.address, pki["ca"], rogue["driver"])
    assert isinstance(other, ssl.SSLError) and "ALERT" in str(other), other
    # The scheduler's own account of both refusals (logged as the connection ends).
    for reason in ("peer did not return a certificate", "certificate verify failed"):
        deadline = time.monotonic() + 10
        while reason not in cluster.scheduler_log():
            assert time.monotonic() < deadline, f"{reason!r} not in the scheduler's log"
            time.sleep(0.05)


def test_a_driver_with_another_cas_certificate_is_refused(pki, rogue, cluster, tmp_path):
    driver = campaign_cli(tmp_path / "out", N, SEED, DURATION, "--scheduler", cluster.address,
                          *tls_options(pki["ca"], *rogue["driver"]))
    out, err = finish(driver, timeout=60)
    assert (driver.returncode, out) == (1, ""), err
    assert f"crf.campaign: no connection to the scheduler at {cluster.address}" in err, err
    assert "is --tls-cert signed by the CA the scheduler trusts" in err
    assert chunk_files(tmp_path / "out") == []


def test_a_scheduler_that_is_not_there_is_named(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        address = f"tcp://127.0.0.1:{s.getsockname()[1]}"
    driver = campaign_cli(tmp_path / "out", N, SEED, DURATION, "--scheduler", address,
                          env={"DASK_DISTRIBUTED__COMM__TIMEOUTS__CONNECT": "2s"})
    out, err = finish(driver, timeout=60)
    assert (driver.returncode, out) == (1, ""), err
    assert f"crf.campaign: no connection to the scheduler at {address}: " in err, err
    assert "--tls-cert" not in err


@pytest.mark.parametrize("args, message", [
    (("--scheduler", "tls://127.0.0.1:8786"),
     "--scheduler tls://127.0.0.1:8786 needs --tls-ca-file, --tls-cert, --tls-key"),
    (("--scheduler", "tls://127.0.0.1:8786", "--tls-ca-file", "CA", "--tls-cert", "CERT"),
     "--scheduler tls://127.0.0.1:8786 needs --tls-key:"),
    (("--scheduler", "tcp://127.0.0.1:8786", "--tls-cert", "CERT", "--tls-key", "KEY"),
     "--tls-cert, --tls-key with --scheduler tcp://127.0.0.1:8786: certificates are for a "
     "tls://HOST:PORT scheduler"),
    (("--scheduler", "127.0.0.1:8786", "--tls-ca-file", "CA"),
     "over tcp:// they would be ignored and the tasks sent unencrypted"),
    (("--workers", "2", "--tls-ca-file", "CA"),
     "--tls-ca-file, --tls-cert and --tls-key are for --scheduler tls://HOST:PORT"),
])
def test_tls_options_that_do_not_fit_the_address_are_refused(args, message, tmp_path, capsys):
    with pytest.raises(SystemExit) as e:
        campaign.main(["--n", "1", "--seed", "1", "--out", str(tmp_path / "out"), *args])
    assert e.value.code == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "out").exists()


def test_tls_files_that_are_missing_or_do_not_match_are_named(pki, tmp_path, capsys):
    address = "tls://127.0.0.1:8786"
    ca, (cert, key), (_, other_key) = pki["ca"], pki["driver"], pki["worker"]
    with pytest.raises(ValueError, match=f"--tls-key {tmp_path / 'nope'}: no such file"):
        campaign.tls_security(address, ca, cert, tmp_path / "nope")
    mismatch = "not a PEM CA, certificate and its key: .*KEY_VALUES_MISMATCH"
    with pytest.raises(ValueError, match=mismatch):
        campaign.tls_security(address, ca, cert, other_key)
    security = campaign.tls_security(address, ca, cert, key)
    assert security.require_encryption
    assert (security.tls_ca_file, security.tls_client_cert, security.tls_client_key) == (
        str(ca), str(cert), str(key))
    assert campaign.tls_security("tcp://127.0.0.1:8786") is None
