<routes>
  <flow id='f0' from='e0'
</routes>
