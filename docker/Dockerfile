# uamc in a container: Debian 12, every dependency from Debian's packages through
# docker/install-deps.sh (the script CI runs), the MPI build (OpenMPI), the whole test suite
# run while building, and uamc as the entry point. docs/CLUSTER.md, "Containers".
#
#   docker build -f docker/Dockerfile -t uamc .          (from the repository root)
#   docker run --rm -v "$PWD":/work uamc run campaigns/ci_smoke.yaml -o results.h5
#   docker run --rm -v "$PWD":/work --entrypoint mpirun uamc \
#       --allow-run-as-root -np 4 uamc run campaigns/ci_smoke.yaml -o results.h5 --threads 2
#
# Build arguments: UAMC_WITH_MPI=OFF for a single-process build; UAMC_RUN_TESTS=0 to skip
# the tests (not recommended: they are what makes the image trustworthy).
FROM debian:12

ARG UAMC_WITH_MPI=ON
ARG UAMC_RUN_TESTS=1
ENV DEBIAN_FRONTEND=noninteractive

# Dependencies first (a layer of their own, rebuilt only when the script changes).
COPY docker/install-deps.sh /tmp/install-deps.sh
RUN bash /tmp/install-deps.sh && rm -rf /var/lib/apt/lists/* /tmp/install-deps.sh

# The sources stay in the image: `uamc report` runs the analysis scripts from them.
COPY . /src/uamc
WORKDIR /src/uamc
RUN cmake -S . -B /src/uamc/build/image -G Ninja -DCMAKE_BUILD_TYPE=Release \
          -DUAMC_WITH_MPI=${UAMC_WITH_MPI} -DUAMC_BUILD_BENCHMARKS=OFF \
 && cmake --build /src/uamc/build/image -j "$(nproc)" \
 && if [ "${UAMC_RUN_TESTS}" = 1 ]; then ctest --test-dir /src/uamc/build/image --output-on-failure -j 2; fi \
 && ln -s /src/uamc/build/image/uamc /usr/local/bin/uamc \
 && uamc --version

# Containers run as root: let OpenMPI's mpirun accept it (as the MPI test does).
ENV OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
WORKDIR /work
ENTRYPOINT ["uamc"]
CMD ["--help"]
