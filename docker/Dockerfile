# The aquafel runtime image: the three role executables, the runner, the scenarios and the
# containers' DDS profile, on a Debian 12 base. The binaries come from the host's build
# (tools/setup.sh), installed into the build context; nothing is compiled in the image.
#
# Without a registry (what CI does; tools/containers.sh makes the context and the base):
#   bash tools/containers.sh image        -> local/aquafel:<hash> and local/aquafel:latest
# BASE=local/debian:bookworm is a debootstrap minbase that already holds the runtime libraries,
# so the RUN below installs nothing and the build runs with --network none.
#
# With a registry (plain debian:12; the RUN installs the libraries from its Debian mirror):
#   ctx=$(mktemp -d) && DESTDIR=$ctx cmake --install build --prefix /opt/aquafel
#   install -m 0755 docker/entry.sh $ctx/opt/aquafel/bin/aquafel-entry
#   cp docker/Dockerfile tools/setup.sh $ctx/
#   docker build --build-arg BASE=debian:12 -t local/aquafel:latest $ctx
ARG BASE=debian:12
FROM ${BASE}
COPY setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh --runtime && rm /tmp/setup.sh
COPY opt/aquafel /opt/aquafel
ENV PATH=/opt/aquafel/bin:$PATH \
    SKIP_DEFAULT_XML_FILE=1
WORKDIR /opt/aquafel/share/aquafel
CMD ["aquafel-server", "--help"]
