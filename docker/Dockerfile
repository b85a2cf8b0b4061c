# aquafel images. Build from the repository root:
#   docker build -f docker/Dockerfile -t aquafel:latest .
# Stage 1 installs the build dependencies with the same script the README uses and builds;
# stage 2 is the runtime image with the three role executables, the runner and the scenarios.
FROM debian:12 AS build
WORKDIR /src
COPY . /src
RUN bash tools/setup.sh \
 && cmake --install build --prefix /opt/aquafel

FROM debian:12 AS runtime
COPY tools/setup.sh /tmp/setup.sh
RUN bash /tmp/setup.sh --runtime && rm /tmp/setup.sh
COPY --from=build /opt/aquafel /opt/aquafel
ENV PATH=/opt/aquafel/bin:$PATH \
    SKIP_DEFAULT_XML_FILE=1
WORKDIR /opt/aquafel/share/aquafel
CMD ["aquafel-server", "--help"]
