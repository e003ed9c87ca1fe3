# The students' single-user image for Zero to JupyterHub (deploy/z2jh/config.yaml): requirements.txt,
# ueejam, nbgitpuller (the book's hub links) and a class directory pre-warmed at build.
#
#   docker build -f deploy/z2jh/Dockerfile -t <registry>/ueejam-explorer:<tag> .     (from the repository root)
#
# The hub's own image is the chart's; jupyterhub here is pinned to the same major version (the chart's
# JupyterHub 5), as a single-user server should be.
FROM python:3.11-slim

ENV PIP_NO_CACHE_DIR=1 \
    OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1 RAYON_NUM_THREADS=1
RUN useradd --create-home --uid 1000 jovyan
COPY requirements.txt /tmp/requirements.txt
RUN pip install -r /tmp/requirements.txt "jupyterhub>=5.3,<6" nbgitpuller==1.3.0
COPY . /opt/ueejam/src
RUN pip install --no-deps /opt/ueejam/src \
    # the app's first figure and a grid of flight times, solved once here; each student's server
    # copies them into a class directory of its own at start (config.yaml: lifecycleHooks)
    && python -m ueejam.classroom.hub --prewarm /opt/ueejam/class \
    && chmod -R a+rX /opt/ueejam/class \
    && rm -rf /opt/ueejam/src

USER jovyan
WORKDIR /home/jovyan
CMD ["jupyterhub-singleuser"]
