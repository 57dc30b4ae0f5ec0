# Every firmware program, for every target it has (toolchains: tools/install-toolchains.sh).
#   make -C firmware          build every image into firmware/images/ (or the program's own folder)
#   make -C firmware check    rebuild each from source and compare with the committed image, byte for byte
#   make -C firmware size     flash / RAM use of each AVR image (avr-size)
#   make -C firmware test     the C protocol library's and crawler-q's learner's host tests
# AVR programs need avr-gcc; PIC C programs need the cached sdcc pic14 (tools/build-sdcc-pic14.sh).
AVR_PROGRAMS  := io-server-firmata crawler-q
PIC_PROGRAMS  := pic14/hello pic14/table1 float-q
# Built for both MCUs: `check` covers both images, `size` the AVR one.
BOTH_PROGRAMS := io-server compact-q
PROGRAMS      := $(AVR_PROGRAMS) $(PIC_PROGRAMS) $(BOTH_PROGRAMS)

.PHONY: all check size test $(PROGRAMS)

all:
	@for p in $(PROGRAMS); do $(MAKE) -s -C $$p || exit 1; done

check:
	@for p in $(PROGRAMS); do echo "== $$p"; $(MAKE) -s -C $$p check || exit 1; done

size:
	@for p in $(AVR_PROGRAMS) $(BOTH_PROGRAMS); do $(MAKE) -s -C $$p size || exit 1; done

test:
	$(MAKE) -C lib test
	$(MAKE) -C crawler-q test
