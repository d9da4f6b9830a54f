# The Debian package (CPack DEB): `./scripts/package.sh` -> build/wheelset_<version>_<arch>.deb.
# The install rules are install.cmake's, under the prefix /usr; Depends are dpkg-shlibdeps' (the
# shared libraries the programs link) plus the Python client's interpreter and modules.
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME wheelset)
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGE_VENDOR "the wheelset-track authors")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY "design optimisation service for railway traction drives")
# Lines of at most 80 characters (lintian: extended-description-line-too-long).
set(CPACK_PACKAGE_DESCRIPTION
    "Models of a railway wheelset's traction drive (torsion and bending, rail and
pads, wheel-rail creep, the converter-fed motor) behind one analysis case:
receptances, spectra, forced response, stability, Hopf and bifurcation
diagrams, design studies, identification and optimisation.
The package holds the command-line program wheelset, the gRPC service
wheelset-server (wheelset.v1, with a job store, TLS and per-user tokens) as a
hardened systemd unit, the MPI design-study program and the Python client with
its plots.")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_PACKAGE_DIRECTORY ${PROJECT_BINARY_DIR})
set(CPACK_STRIP_FILES TRUE)  # lintian: unstripped-binary-or-object
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)  # wheelset_<version>_<arch>.deb
set(CPACK_DEBIAN_PACKAGE_MAINTAINER "${WHEELSET_MAINTAINER}")
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_PRIORITY optional)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)
# Appended to by shlibdeps. The Python client: the interpreter, grpcio, protobuf; its plots and the
# MPI launcher only recommended.
set(CPACK_DEBIAN_PACKAGE_DEPENDS "python3, python3-grpcio, python3-protobuf")
set(CPACK_DEBIAN_PACKAGE_RECOMMENDS "python3-matplotlib, python3-numpy, openmpi-bin")
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
    ${WHEELSET_PACKAGING_DIR}/debian/conffiles ${WHEELSET_PACKAGING_DIR}/debian/postinst
    ${WHEELSET_PACKAGING_DIR}/debian/prerm ${WHEELSET_PACKAGING_DIR}/debian/postrm)
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION TRUE)  # maintainer scripts 0755, conffiles 0644
include(CPack)
