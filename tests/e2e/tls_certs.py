"""Certificates for the TLS tests (tls_server.py, tls_reload.py), made by the openssl command:
CAs, server certificates (SAN DNS:localhost, IP:127.0.0.1), client certificates (CN = the user)
and certificates valid only in the past (`openssl ca -startdate/-enddate`: OpenSSL 3.0's x509 and
req take no dates). EC P-256 keys: made in milliseconds."""
import os
import subprocess

# A test's certificates need only outlive the test; one day leaves room for a clock skew.
VALID_DAYS = 1
# An expired certificate: valid for a day, years ago (YYYYMMDDHHMMSSZ, as `openssl ca` takes them).
EXPIRED_START, EXPIRED_END = "20200101000000Z", "20200102000000Z"

CA_CONFIG = """[req]
distinguished_name = dn
[dn]
[ca]
default_ca = local
[local]
database = {dir}/index.txt
new_certs_dir = {dir}
serial = {dir}/serial
default_md = sha256
default_days = {days}
policy = any
unique_subject = no
[any]
commonName = supplied
[ca_ext]
basicConstraints = critical, CA:TRUE
keyUsage = critical, keyCertSign, cRLSign
subjectKeyIdentifier = hash
[server_ext]
basicConstraints = CA:FALSE
keyUsage = critical, digitalSignature
extendedKeyUsage = serverAuth
subjectAltName = DNS:localhost, IP:127.0.0.1
[client_ext]
basicConstraints = CA:FALSE
keyUsage = critical, digitalSignature
extendedKeyUsage = clientAuth
"""


def _openssl(*args):
    p = subprocess.run(["openssl", *args], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"openssl {' '.join(args)}: {p.stderr}")


class CA:
    """A certificate authority in `directory` (its own config, database and serial file)."""

    def __init__(self, directory, name):
        self.dir = os.path.join(directory, name)
        os.makedirs(self.dir)
        self.config = os.path.join(self.dir, "ca.cnf")
        with open(self.config, "w") as f:
            f.write(CA_CONFIG.format(dir=self.dir, days=VALID_DAYS))
        open(os.path.join(self.dir, "index.txt"), "w").close()
        with open(os.path.join(self.dir, "serial"), "w") as f:
            f.write("1000\n")
        self.cert, self.key = os.path.join(self.dir, "ca.pem"), os.path.join(self.dir, "ca.key")
        _openssl("req", "-config", self.config, "-x509", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:P-256",
                 "-nodes", "-keyout", self.key, "-out", self.cert, "-subj", f"/CN={name}", "-days", str(VALID_DAYS),
                 "-extensions", "ca_ext")

    def issue(self, name, common_name, client=False, expired=False):
        """A certificate (server, or client with `client`) and its key signed by this CA:
        (cert path, key path); `expired`: valid only in 2020."""
        key, csr, cert = (os.path.join(self.dir, name + ext) for ext in (".key", ".csr", ".pem"))
        _openssl("req", "-config", self.config, "-new", "-newkey", "ec", "-pkeyopt", "ec_paramgen_curve:P-256",
                 "-nodes", "-keyout", key, "-out", csr, "-subj", f"/CN={common_name}")
        dates = ["-startdate", EXPIRED_START, "-enddate", EXPIRED_END] if expired else []
        _openssl("ca", "-config", self.config, "-batch", "-notext", "-in", csr, "-out", cert, "-cert", self.cert,
                 "-keyfile", self.key, "-extensions", "client_ext" if client else "server_ext", *dates)
        return cert, key
