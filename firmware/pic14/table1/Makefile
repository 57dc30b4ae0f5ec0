# table1: the paper's Table 1 (float vs 8-bit integer +, *, / on the PIC16F877) with sdcc; see table1.c.
#   make            table1.hex, table1.cod, table1.map (needs the sdcc pic14 cache, tools/build-sdcc-pic14.sh)
#   make tether     run it in tether's emulator: one line per operation, "name mean min max" in cycles
#   make gpsim      the same run in gpsim (the independent check)
#   make words      program words: the first call of each operation and each further call
#   make check      recompile and compare with the committed table1.hex
TETHER_SDCC_PIC14_DIR ?= $(HOME)/.cache/tether/sdcc-pic14
SDCC   := $(TETHER_SDCC_PIC14_DIR)/bin/sdcc
P14LIB := $(TETHER_SDCC_PIC14_DIR)/share/sdcc/lib/pic14
LKR    := /usr/share/gputils/lkr/16f877_g.lkr
REPO   := ../../..
CFLAGS := -mpic14 -p16f877 --std-c99 --no-warn-non-free --disable-warning 126
LIBS   := $(P14LIB)/libsdcc.lib $(P14LIB)/pic16f877.lib
FLASH_WORDS := 8192

.PHONY: all tether gpsim words check clean

all: table1.hex

# Built in a temporary folder: gpasm -c (which sdcc runs) deletes a .hex / .cod beside the object.
table1.hex: table1.c ../pic16f877.h
	@t=$$(mktemp -d); mkdir $$t/table1 && cp table1.c $$t/table1/ && cp ../pic16f877.h $$t/ \
	    && (cd $$t/table1 && $(SDCC) $(CFLAGS) -c table1.c -o table1.o \
	    && gplink -q -m -s $(LKR) -o table1.hex table1.o $(LIBS)) \
	    && cp $$t/table1/table1.hex $$t/table1/table1.cod $$t/table1/table1.map .; r=$$?; rm -rf $$t; exit $$r

tether: table1.hex
	cd $(REPO) && cargo run -q -p tether-bridge -- emulate --mcu pic16f877 \
	    --image firmware/pic14/table1/table1.hex --until-symbol _done

gpsim: table1.hex
	$(REPO)/tools/gpsim-usart table1.cod _done

# words(variant) = program words of a build with -DONLY=<row> [-DTWICE]; rows 7 and 8 are the copies.
words:
	@t=$$(mktemp -d); mkdir $$t/table1 && cp table1.c hexwords.py $$t/table1/ && cp ../pic16f877.h $$t/; \
	cd $$t/table1 && w() { $(SDCC) $(CFLAGS) $$1 -c table1.c -o v.o >/dev/null && \
	    gplink -q -s $(LKR) -o v.hex v.o $(LIBS) && python3 hexwords.py v.hex; }; \
	fcopy=$$(w -DONLY=7); fcopy2=$$(w "-DONLY=7 -DTWICE"); ucopy=$$(w -DONLY=8); ucopy2=$$(w "-DONLY=8 -DTWICE"); \
	printf '%-7s %17s %19s %16s\n' op "words, first call" "words, each further" "% of 8K words"; \
	for op in 1:float+:f 2:float*:f 3:float/:f 4:uint8+:u 5:uint8*:u 6:uint8/:u; do n=$${op%%:*}; k=$${op##*:}; \
	    name=$${op#*:}; name=$${name%:*}; \
	    if [ $$k = f ]; then base=$$fcopy; base2=$$fcopy2; else base=$$ucopy; base2=$$ucopy2; fi; \
	    one=$$(w -DONLY=$$n); two=$$(w "-DONLY=$$n -DTWICE"); \
	    printf '%-7s %17d %19d %15.2f%%\n' $$name $$((one-base)) $$((two-one-(base2-base))) \
	        $$(python3 -c "print(100*($$one-$$base)/$(FLASH_WORDS))"); done; \
	cd /; rm -rf $$t

check:
	@t=$$(mktemp -d); mkdir $$t/table1 && cp table1.c $$t/table1/ && cp ../pic16f877.h $$t/ \
	    && (cd $$t/table1 && $(SDCC) $(CFLAGS) -c table1.c -o table1.o \
	    && gplink -q -s $(LKR) -o table1.hex table1.o $(LIBS)) \
	    && cmp $$t/table1/table1.hex table1.hex && echo "table1.hex: identical"; r=$$?; rm -rf $$t; exit $$r

clean:
	rm -f table1.hex table1.cod table1.map
