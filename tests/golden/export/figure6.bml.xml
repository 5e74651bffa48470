<?xml version="1.0" encoding="UTF-8"?>
<bml xmlns="http://www.bml-initiative.org/bml/bml-1.0" xmlns:ruth="urn:ruth-workbench:bml:1" id="ruth1" characterId="RUTH">
  <speech id="s1" ruth:voice="kal">
    <text><sync id="w0" ruth:register="HL" ruth:accent="L+H*" ruth:jog="TR"/>far <sync id="w1" ruth:accent="!H*" ruth:tone="H-" ruth:jog=""/>greater <sync id="w2" ruth:register="HL-H" ruth:brow="1+2"/>than <sync id="w3"/>any <sync id="w4" ruth:accent="L+H*" ruth:jog="D*"/>similar <sync id="w5" ruth:accent="!H*" ruth:tone="L-" ruth:brow="" ruth:pos="nn"/>object <sync id="w6" ruth:register="L" ruth:accent="L+H*" ruth:jog="U*"/>ever <sync id="w7" ruth:accent="L+!H*" ruth:tone="L-L%"/>discovered<sync id="w8"/></text>
  </speech>
  <head id="jog0" lexeme="TILT_RIGHT_NOD" repetition="1" amount="1" start="s1:w0-0.220" strokeStart="s1:w0" stroke="s1:w0+0.288" strokeEnd="s1:w1+0.270" end="s1:w1+0.627" ruth:code="TR" ruth:kind="underliner" ruth:words="0-1"/>
  <faceLexeme id="brow1" lexeme="RAISE_BROWS" amount="0.8" start="s1:w1+0.597" attackPeak="s1:w4" relax="s1:w5+0.207" end="s1:w5+0.633" ruth:code="1+2" ruth:kind="underliner" ruth:words="2-5"/>
  <head id="jog2" lexeme="NOD" repetition="1" amount="1" start="s1:w4+0.035" strokeStart="s1:w4+0.185" stroke="s1:w4+0.185" strokeEnd="s1:w4+0.185" end="s1:w4+0.385" ruth:code="D*" ruth:kind="baton" ruth:words="4-4"/>
  <head id="jog3" lexeme="NOD_UP" repetition="1" amount="1" start="s1:w5+0.656" strokeStart="s1:w6+0.053" stroke="s1:w6+0.053" strokeEnd="s1:w6+0.053" end="s1:w7+0.006" ruth:code="U*" ruth:kind="baton" ruth:words="6-6"/>
</bml>
