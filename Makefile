# The two commands of the README: `make run` and `make test`.
.PHONY: all deps build debug test run bench clean

all: build

deps:
	./scripts/install-deps.sh

build: deps
	cmake --preset release
	cmake --build --preset release

debug: deps
	cmake --preset debug
	cmake --build --preset debug

test: debug
	ctest --preset debug

run: build
	./scripts/showcase.sh

bench: build
	./build/bin/bench_step
	./build/bin/formation bench --json

clean:
	rm -rf build build-debug out
