# The PIC16F877 corpus: gpasm sources, and the images the tests run (committed, see PROVENANCE.md).
#   make        rebuild the .hex / .cod / .lst here
#   make check  rebuild into a scratch folder and compare with the committed files: the .hex byte for
#               byte; the .cod and .lst except gpasm's build date and time (the .cod directory block's
#               date and time bytes, offsets 321..329; the .lst page headers, which carry it)
GPASM ?= gpasm
PROGRAMS := arith jumptable indirect qlearn tmr0int eeprom usart timers adc pwm compare capture pgmread cmptmr2 txtiming

all: $(PROGRAMS:=.hex)

%.hex: %.asm
	$(GPASM) -a inhx8m $<

check:
	@tmp=$$(mktemp -d); for p in $(PROGRAMS); do \
	  cp $$p.asm $$tmp/ && (cd $$tmp && $(GPASM) -a inhx8m $$p.asm >/dev/null) || exit 1; \
	  cmp $$p.hex $$tmp/$$p.hex || exit 1; \
	  cmp -n 321 $$p.cod $$tmp/$$p.cod && cmp -i 330 $$p.cod $$tmp/$$p.cod || exit 1; \
	  grep -av 'PAGE  *[0-9]*$$' $$p.lst > $$tmp/$$p.a; grep -av 'PAGE  *[0-9]*$$' $$tmp/$$p.lst > $$tmp/$$p.b; \
	  cmp $$tmp/$$p.a $$tmp/$$p.b || exit 1; \
	done; rm -rf $$tmp; echo "pic corpus: all images rebuild identically"

.PHONY: all check
